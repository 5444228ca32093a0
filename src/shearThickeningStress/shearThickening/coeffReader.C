#include "coeffReader.H"
#include "IOstreams.H"
#include "OStringStream.H"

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


namespace
{

const dictionary& subDictOrEmpty(const dictionary& parent, const word& key)
{
    const entry* e = parent.findEntry(key, keyType::LITERAL);
    if (!e)
    {
        return dictionary::null;
    }
    if (!e->isDict())
    {
        FatalIOErrorInFunction(parent)
            << "Entry " << key << " must be a dictionary, " << key
            << " { ... }" << exit(FatalIOError);
    }
    return e->dict();
}

// An entry's value for a message, as written (words unquoted)
std::string entryText(const dictionary& d, const word& key)
{
    const entry* e = d.findEntry(key, keyType::LITERAL);
    if (e->isDict())
    {
        return "{ ... }";
    }
    OStringStream os;
    const tokenList& tokens = e->stream();
    forAll(tokens, i)
    {
        os << (i ? " " : "") << tokens[i];
    }
    return os.str();
}

} // End anonymous namespace


coeffReader::coeffReader(const dictionary& dict, const word& owner)
:
    dict_(dict),
    owner_(owner),
    parent_(nullptr),
    sub_(),
    known_()
{}


coeffReader::coeffReader(coeffReader& parent, const word& key)
:
    dict_((parent.known(key), subDictOrEmpty(parent.dict_, key))),
    owner_(parent.owner_),
    parent_(&parent),
    sub_(key),
    known_()
{}


const dictionary* coeffReader::lookup(const word& key)
{
    known(key);
    if (dict_.found(key, keyType::LITERAL))
    {
        return &dict_;
    }
    if (parent_ && parent_->dict_.found(key, keyType::LITERAL))
    {
        WarningInFunction
            << key << " in " << owner_ << "Coeffs is read, but belongs in"
            << " its subdictionary " << sub_ << ": write it as " << sub_
            << " { " << key << ' ' << entryText(parent_->dict_, key).c_str()
            << "; }" << endl;
        return &parent_->dict_;
    }
    return nullptr;
}


void coeffReader::known(const word& key)
{
    if (!known_.found(key))
    {
        known_.append(key);
    }
    if (parent_)
    {
        // the old spelling in the parent is not unknown there
        parent_->known(key);
    }
}


bool coeffReader::found(const word& key)
{
    return lookup(key);
}


void coeffReader::reportDefault(const word& key, const string& value) const
{
    // a subdictionary's defaults are not the user's business
    if (!parent_)
    {
        Info<< "    " << owner_ << ": " << key << " not given, default "
            << value.c_str() << endl;
    }
}


scalar coeffReader::readScalar
(
    const dictionary& dict,
    const word& key,
    const dimensionSet* dims
) const
{
    const entry* e = dict.findEntry(key, keyType::LITERAL);
    if (e->isDict())
    {
        FatalIOErrorInFunction(dict)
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
            FatalIOErrorInFunction(dict)
                << "Entry " << key << ": dimensions " << read
                << " do not match the expected " << *dims
                << exit(FatalIOError);
        }
        is >> t;
    }
    if (!t.isNumber())
    {
        FatalIOErrorInFunction(dict)
            << "Entry " << key << ": expected a number, found " << t.info()
            << exit(FatalIOError);
    }
    if (!is.eof())
    {
        FatalIOErrorInFunction(dict)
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
    const dictionary* d = lookup(key);
    if (!d)
    {
        reportDefault(key, Foam::name(deflt));
        return deflt;
    }
    const scalar v = readScalar(*d, key, dims);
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
    const dictionary* d = lookup(key);
    if (!d)
    {
        FatalIOErrorInFunction(dict_)
            << "Entry " << key << " missing: " << why << "; allowed: "
            << range << exit(FatalIOError);
    }
    const scalar v = readScalar(*d, key, nullptr);
    checkRange(key, v, lo, loIncl, hi, hiIncl, range);
    return v;
}


Switch coeffReader::getSwitch(const word& key, const bool deflt)
{
    const dictionary* d = lookup(key);
    if (!d)
    {
        reportDefault(key, deflt ? "on" : "off");
        return Switch(deflt);
    }
    const word w(d->get<word>(key, keyType::LITERAL));
    const Switch sw(w, true);
    if (!sw.valid())
    {
        FatalIOErrorInFunction(*d)
            << key << ' ' << w << ": unknown; allowed: on off yes no"
            << " true false" << exit(FatalIOError);
    }
    return sw;
}


wordList coeffReader::getWords(const word& key, const wordList& allowed)
{
    const dictionary* d = lookup(key);
    if (!d)
    {
        reportDefault(key, "()");
        return wordList();
    }
    const wordList ws(d->get<wordList>(key, keyType::LITERAL));
    for (const word& w : ws)
    {
        if (!allowed.found(w))
        {
            FatalIOErrorInFunction(*d)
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

void coeffReader::failUnknown() const
{
    for (const entry& e : dict_)
    {
        const word& key = e.keyword();
        if (!known_.found(key))
        {
            FatalIOErrorInFunction(dict_)
                << owner_ << "Coeffs " << sub_ << ": unknown entry " << key
                << "; did you mean "
                << closestName(key, known_) << "?  Known: "
                << joinWords(known_).c_str() << exit(FatalIOError);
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
