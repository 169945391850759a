// The Catch2 main of the aiw test binary.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
