/*---------------------------------------------------------------------------*\
Description
    A correct Foam::dictionary::digest() for OpenFOAM v1912 builds where it
    fails (Debian 13's, built with GCC 14): the SHA1 stream buffer of v1912
    defines xsputn() but not overflow(), so a character written one at a
    time sets badbit and digest() of any function object dictionary stops
    the run with 'error in IOstream "sha1"'.  Later OpenFOAM versions give
    that buffer an overflow(); this buffer has one too.

    Built as platforms/lib/dictionaryDigestFix/libOpenFOAM.so, exporting
    this one function and loading Debian's /usr/lib/libOpenFOAM.so for
    everything else: with that folder on LD_LIBRARY_PATH (etc/bashrc) a
    program asking for libOpenFOAM.so gets both, this definition first.
    Allwmake builds it only where dictionaryDigestCheck shows the bug.
\*---------------------------------------------------------------------------*/

#include "dictionary.H"
#include "OSstream.H"
#include "SHA1.H"

namespace
{

// Feeds everything written, in blocks or character by character, to a SHA1
class sha1Buffer
:
    public std::streambuf
{
    Foam::SHA1 sha1_;

protected:

    int_type overflow(int_type c) override
    {
        if (!traits_type::eq_int_type(c, traits_type::eof()))
        {
            const char ch = traits_type::to_char_type(c);
            sha1_.append(&ch, 1);
        }
        return traits_type::not_eof(c);
    }

    std::streamsize xsputn(const char* s, std::streamsize n) override
    {
        sha1_.append(s, n);
        return n;
    }

public:

    Foam::SHA1Digest digest()
    {
        return sha1_.digest();
    }
};

} // End anonymous namespace


Foam::SHA1Digest Foam::dictionary::digest() const
{
    sha1Buffer buf;
    std::ostream stream(&buf);
    OSstream os(stream, "sha1");

    for (const entry& e : *this)
    {
        os << e;
    }

    return buf.digest();
}
