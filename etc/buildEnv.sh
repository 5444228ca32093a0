# Build environment for compiling this project against Debian's OpenFOAM v1912
# (binaries/libraries in /usr, no headers, no wmake). Sourced by Allwmake.
# Headers and wmake come from Debian's own source package of the installed
# version (or the upstream tarball it is built from, etc/getOpenFOAMSource),
# unpacked once under build/openfoam-src; libraries are linked from
# /usr/lib so the ABI matches what Debian's solvers load.
# Flags match debian/rules: Gcc, linux64, DP, 32-bit labels, Opt, and the
# compiler flags of dpkg-buildflags with hardening=+all (Debian's patch adds
# them to wmake's c++ rule; the upstream rules get them here instead).

STS_DIR="${STS_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
export STS_DIR
export STS_SRCDIR="$STS_DIR/build/openfoam-src"

export WM_PROJECT=OpenFOAM
export WM_PROJECT_VERSION=v1912
export WM_PROJECT_DIR="$STS_SRCDIR"
export WM_DIR="$STS_SRCDIR/wmake"
export WM_ARCH=linux64
export WM_ARCH_OPTION=64
export WM_COMPILER=Gcc
export WM_COMPILER_TYPE=system
export WM_COMPILER_LIB_ARCH=64
export WM_PRECISION_OPTION=DP
export WM_LABEL_SIZE=32
export WM_LABEL_OPTION=Int32
export WM_COMPILE_OPTION=Opt
export WM_MPLIB=SYSTEMOPENMPI
export WM_OSTYPE=POSIX
export WM_OPTIONS=linux64GccDPInt32Opt
export WM_NCOMPPROCS="${WM_NCOMPPROCS:-$(nproc 2>/dev/null || echo 1)}"
export FOAM_SRC="$STS_SRCDIR/src"
export LIB_SRC="$FOAM_SRC"
export FOAM_LIBBIN=/usr/lib
export FOAM_APPBIN=/usr/bin
export FOAM_USER_LIBBIN="$STS_DIR/platforms/lib"
export FOAM_USER_APPBIN="$STS_DIR/platforms/bin"
export PATH="$WM_DIR:$STS_SRCDIR/bin:$PATH"
export DEB_BUILD_MAINT_OPTIONS=hardening=+all
if ! grep -qs dpkg-buildflags "$WM_DIR/rules/General/Gcc/c++"
then
    FOAM_EXTRA_CXXFLAGS="$(dpkg-buildflags --get CXXFLAGS) ${FOAM_EXTRA_CXXFLAGS:-}"
    export FOAM_EXTRA_CXXFLAGS
fi
