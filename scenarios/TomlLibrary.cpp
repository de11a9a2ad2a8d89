// toml++'s compiled part, built into cropline instead of loaded from libtomlplusplus.so (one
// shared library fewer at every start of a process; see engine/detail/FmtLibrary.cpp). Every
// other translation unit includes toml++ with TOML_HEADER_ONLY=0 and sees declarations only.

#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
