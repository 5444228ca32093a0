#include "coeffReader.H"
#include "IOstreams.H"

namespace Foam
{

label editDistance(const std::string& a, const std::string& b)
{
    // One row of the dynamic programme: d[j] = distance(a[0..i), b[0..j))
    List<label> d(b.size() + 1);
    forAll(d, j) d[j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
    {
        label diag = d[0];
        d[0] = i;
        for (size_t j = 1; j <= b.size(); ++j)
        {
            const label up = d[j];
            d[j] = min
            (
                min(d[j] + 1, d[j - 1] + 1),
                diag + (a[i - 1] == b[j - 1] ? 0 : 1)
            );
            diag = up;
        }
    }
    return d[b.size()];
}


word closestName(const word& w, const UList<word>& candidates)
{
    word best;
    label bestD = labelMax;
    for (const word& c : candidates)
    {
        const label dist = editDistance(w, c);
        if (dist < bestD)
        {
            bestD = dist;
            best = c;
        }
    }
    return best;
}


string joinWords(const UList<word>& words)
{
    string out;
    for (const word& w : words)
    {
        out += (out.empty() ? "" : " ") + w;
    }
    return out;
}


coeffReader::coeffReader(const dictionary& dict, const word& owner)
:
    dict_(dict),
    owner_(owner),
    known_()
{}


void coeffReader::known(const word& key)
{
    if (!known_.found(key))
    {
        known_.append(key);
    }
}


bool coeffReader::found(const word& key)
{
    known(key);
    return dict_.found(key, keyType::LITERAL);
}


void coeffReader::reportDefault(const word& key, const string& value) const
{
    Info<< "    " << owner_ << ": " << key << " not given, default "
        << value.c_str() << endl;
}


scalar coeffReader::readScalar
(
    const word& key,
    const dimensionSet* dims
) const
{
    const entry* e = dict_.findEntry(key, keyType::LITERAL);
    if (e->isDict())
    {
        FatalIOErrorInFunction(dict_)
            << "Entry " << key << " is a dictionary; expected a number"
            << exit(FatalIOError);
    }
    ITstream& is = e->stream();
    is.rewind();
    token t(is);
    if (dims && t.isWord() && t.wordToken() == key)
    {
        is >> t;    // the old form "PiStar PiStar [dims] value"
    }
    if (dims && t.isPunctuation() && t.pToken() == token::BEGIN_SQR)
    {
        // OpenFOAM's own dimensioned read aborts (a signal) on a mismatch
        is.putBack(t);
        const dimensionSet read(is);
        if (read != *dims)
        {
            FatalIOErrorInFunction(dict_)
                << "Entry " << key << ": dimensions " << read
                << " do not match the expected " << *dims
                << exit(FatalIOError);
        }
        is >> t;
    }
    if (!t.isNumber())
    {
        FatalIOErrorInFunction(dict_)
            << "Entry " << key << ": expected a number, found " << t.info()
            << exit(FatalIOError);
    }
    if (!is.eof())
    {
        FatalIOErrorInFunction(dict_)
            << "Entry " << key << ": expected one number, found more tokens"
            << exit(FatalIOError);
    }
    return t.number();
}


void coeffReader::checkRange
(
    const word& key,
    const scalar v,
    const scalar lo,
    const bool loIncl,
    const scalar hi,
    const bool hiIncl,
    const char* range
) const
{
    const bool ok =
        (loIncl ? v >= lo : v > lo) && (hiIncl ? v <= hi : v < hi);
    if (!ok)
    {
        FatalIOErrorInFunction(dict_)
            << "Coefficient " << key << " = " << v
            << " is out of range; allowed: " << range
            << exit(FatalIOError);
    }
}


scalar coeffReader::get
(
    const word& key,
    const scalar deflt,
    const scalar lo,
    const bool loIncl,
    const scalar hi,
    const bool hiIncl,
    const char* range,
    const dimensionSet* dims
)
{
    if (!found(key))
    {
        reportDefault(key, Foam::name(deflt));
        return deflt;
    }
    const scalar v = readScalar(key, dims);
    checkRange(key, v, lo, loIncl, hi, hiIncl, range);
    return v;
}


scalar coeffReader::getRequired
(
    const word& key,
    const scalar lo,
    const bool loIncl,
    const scalar hi,
    const bool hiIncl,
    const char* range,
    const char* why
)
{
    if (!found(key))
    {
        FatalIOErrorInFunction(dict_)
            << "Entry " << key << " missing: " << why << "; allowed: "
            << range << exit(FatalIOError);
    }
    const scalar v = readScalar(key, nullptr);
    checkRange(key, v, lo, loIncl, hi, hiIncl, range);
    return v;
}


Switch coeffReader::getSwitch(const word& key, const bool deflt)
{
    if (!found(key))
    {
        reportDefault(key, deflt ? "on" : "off");
        return Switch(deflt);
    }
    const word w(dict_.get<word>(key, keyType::LITERAL));
    const Switch sw(w, true);
    if (!sw.valid())
    {
        FatalIOErrorInFunction(dict_)
            << key << ' ' << w << ": unknown; allowed: on off yes no"
            << " true false" << exit(FatalIOError);
    }
    return sw;
}


wordList coeffReader::getWords(const word& key, const wordList& allowed)
{
    if (!found(key))
    {
        reportDefault(key, "()");
        return wordList();
    }
    const wordList ws(dict_.get<wordList>(key, keyType::LITERAL));
    for (const word& w : ws)
    {
        if (!allowed.found(w))
        {
            FatalIOErrorInFunction(dict_)
                << "Unknown " << key << " entry " << w << "; allowed: "
                << joinWords(allowed).c_str() << exit(FatalIOError);
        }
    }
    return ws;
}


void coeffReader::warnUnknown() const
{
    for (const entry& e : dict_)
    {
        const word& key = e.keyword();
        if (!known_.found(key))
        {
            WarningInFunction
                << owner_ << "Coeffs: unknown entry " << key
                << " (ignored); did you mean "
                << closestName(key, known_) << "?  Known: "
                << joinWords(known_).c_str() << endl;
        }
    }
}

void coeffReader::warnMisplaced(const dictionary& parent) const
{
    for (const entry& e : parent)
    {
        const word& key = e.keyword();
        if (known_.found(key))
        {
            WarningInFunction
                << "Entry " << key << " in " << parent.dictName()
                << " {} is not read (the run uses the value of "
                << owner_ << "Coeffs or its default): move it into "
                << owner_ << "Coeffs {}" << endl;
        }
    }
}

} // End namespace Foam
