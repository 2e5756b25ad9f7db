// The one way our code includes Simbody.
//
// Debian's Simbody 3.7 is compiled without NDEBUG, and SimTK::CacheEntryInfo
// (StateImpl.h) has extra members unless NDEBUG is defined. A translation unit
// compiled with -DNDEBUG sees a different object layout and crashes (seen: a
// segfault in realizeTopology()). Refuse to build such a TU at all.
#pragma once
#ifdef NDEBUG
#error "handsim: Simbody headers must not be compiled with NDEBUG (Debian's Simbody is built without it)"
#endif
#include <Simbody.h>
