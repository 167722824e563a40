// doctest's main: Debian's doctest 2.4.9 ships no ready-made test main.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
