/*---------------------------------------------------------------------------*\
Class
    Foam::coeffReader

Description
    Reads the entries of a coefficient dictionary with their defaults and
    range checks, and remembers which keys it knows, so that every other
    key (a misspelling, say) is reported with the closest known name.

    Each missing entry that has a default is printed with the value used.
    A value out of range, a word not among the allowed ones, or a value
    that cannot be read (wrong type, wrong dimensions) is a fatal IO error
    naming the entry.

    A reader of a subdictionary (numerics {}) prints no defaults, makes an
    unknown entry fatal (failUnknown), and still reads an entry written in
    the parent dictionary, with a warning naming where it belongs (the
    spelling from before the entry moved).

    OpenFOAM's own checked reads (dictionary::getCheckOrDefault,
    Enum::getOrDefault) are not used: their messages name neither the
    allowed range nor, for a bad word, the entry, and they print no
    default.
\*---------------------------------------------------------------------------*/

#ifndef coeffReader_H
#define coeffReader_H

#include "dictionary.H"
#include "dimensionSet.H"
#include "Enum.H"
#include "Switch.H"
#include "DynamicList.H"

namespace Foam
{

//- Levenshtein distance: single-character insertions, deletions and
//  substitutions turning a into b
label editDistance(const std::string& a, const std::string& b);

//- The candidate nearest to w in edit distance (the first of equals)
word closestName(const word& w, const UList<word>& candidates);

//- "a b c" for messages (Enum's own output is "3(a b c)")
string joinWords(const UList<word>& words);


class coeffReader
{
    const dictionary& dict_;
    const word owner_;          // "shearThickening": prefix of messages
    coeffReader* parent_;       // a subdictionary's reader: the parent's
    const word sub_;            // ... and its key ("numerics")
    DynamicList<word> known_;

    //- The dictionary holding key: this one, or (a subdictionary's reader,
    //  with a warning) the parent; nullptr where neither has it
    const dictionary* lookup(const word& key);

    //- The entry's tokens in dict as a scalar, with optional dimensions
    //  first
    scalar readScalar
    (
        const dictionary& dict,
        const word& key,
        const dimensionSet* dims
    ) const;

    void checkRange
    (
        const word& key,
        const scalar v,
        const scalar lo,
        const bool loIncl,
        const scalar hi,
        const bool hiIncl,
        const char* range
    ) const;

    void reportDefault(const word& key, const string& value) const;

public:

    coeffReader(const dictionary& dict, const word& owner);

    //- The reader of parent's optional subdictionary key (empty if absent;
    //  a fatal error if key is there but not a dictionary)
    coeffReader(coeffReader& parent, const word& key);

    const dictionary& dict() const { return dict_; }

    //- Declare a key the model knows but reads elsewhere or not at all in
    //  the present mode (chiMax without jamming limit, say)
    void known(const word& key);

    //- Whether the entry is present (the key becomes known)
    bool found(const word& key);

    //- Scalar in lo <(=) v <(=) hi; deflt (printed) when absent.  With
    //  dims the value may carry dimensions, which must match.
    scalar get
    (
        const word& key,
        const scalar deflt,
        const scalar lo,
        const bool loIncl,
        const scalar hi,
        const bool hiIncl,
        const char* range,
        const dimensionSet* dims = nullptr
    );

    //- Scalar without a default: a missing entry is a fatal error saying
    //  why it is needed
    scalar getRequired
    (
        const word& key,
        const scalar lo,
        const bool loIncl,
        const scalar hi,
        const bool hiIncl,
        const char* range,
        const char* why
    );

    //- One of the words of names; deflt (printed) when absent
    template<class EnumType>
    EnumType choice
    (
        const word& key,
        const Enum<EnumType>& names,
        const EnumType deflt
    );

    //- on/off/yes/no/true/false; deflt (printed) when absent
    Switch getSwitch(const word& key, const bool deflt);

    //- A list of words, each among allowed; empty (printed) when absent
    wordList getWords(const word& key, const wordList& allowed);

    //- Warn about every entry whose key is not known, naming the closest
    //  known key
    void warnUnknown() const;

    //- The same as a fatal error
    void failUnknown() const;

    //- Warn for each known coefficient written in the dictionary around
    //  the coefficients (laminar {} instead of laminar { <model>Coeffs {} }),
    //  where the model never reads it
    void warnMisplaced(const dictionary& parent) const;
};


// * * * * * * * * * * * * * * Template definitions * * * * * * * * * * * * //

template<class EnumType>
EnumType coeffReader::choice
(
    const word& key,
    const Enum<EnumType>& names,
    const EnumType deflt
)
{
    const dictionary* d = lookup(key);
    if (!d)
    {
        reportDefault(key, names[deflt]);
        return deflt;
    }
    const word w(d->get<word>(key, keyType::LITERAL));
    if (!names.found(w))
    {
        FatalIOErrorInFunction(*d)
            << key << ' ' << w << ": unknown; allowed: "
            << joinWords(names.toc()).c_str() << exit(FatalIOError);
    }
    return names[w];
}

} // End namespace Foam

#endif
