/*---------------------------------------------------------------------------*\
Application
    dictionaryDigestCheck

Description
    Checks Foam::dictionary::digest() of the OpenFOAM libraries it runs
    with (functionObjectList compares digests to notice a changed function
    object).  Exit status
        0: the digest is the SHA1 of the entries as written;
        2: it works but hashes less: v1912's SHA1 stream buffer has no
           overflow(), and Debian 12's build loses the characters that go
           through it (the quotes of a string) without an error;
        1: digest() fails (Debian 13's GCC 14 build: 'error in IOstream
           "sha1"', which stops every run with function objects).
\*---------------------------------------------------------------------------*/

#include "dictionary.H"
#include "IStringStream.H"
#include "OStringStream.H"
#include "SHA1.H"

#include <algorithm>

using namespace Foam;

int main()
{
    FatalError.throwExceptions();
    FatalIOError.throwExceptions();

    // Words, a sub-dictionary, a list and a string: as a function object has
    IStringStream is
    (
        "probes { type probes; libs (sampling); fields (U p);"
        " probeLocations ((0 0 0)); } name \"a b\"; n 1;"
    );
    const dictionary dict(is);

    OStringStream os;
    for (const entry& e : dict)
    {
        os << e;
    }
    const SHA1Digest expected = SHA1(os.str()).digest();

    try
    {
        const SHA1Digest digest = dict.digest();
        if (digest == expected)
        {
            Info<< "dictionary::digest() correct" << endl;
            return 0;
        }
        std::string unquoted(os.str());
        unquoted.erase
        (
            std::remove(unquoted.begin(), unquoted.end(), '"'),
            unquoted.end()
        );
        if (digest == SHA1(unquoted).digest())
        {
            Info<< "dictionary::digest() works, without the quote characters"
                << endl;
            return 2;
        }
        Info<< "dictionary::digest() wrong: " << digest
            << " instead of " << expected << endl;
    }
    catch (const Foam::error& err)
    {
        Info<< "dictionary::digest() fails: " << err.message().c_str() << endl;
    }
    return 1;
}
