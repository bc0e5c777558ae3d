# GEARQUAD_SANITIZE=ON builds the library, the tools and the tests with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC or Clang). UB is made fatal so that ctest and the fuzz
# script (scripts/fuzz_inputs.py) see it as a crash, not as a message on stderr.
# Included from the top-level CMakeLists.txt before any target is defined.
option(GEARQUAD_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(GEARQUAD_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "GEARQUAD_SANITIZE needs GCC or Clang (got ${CMAKE_CXX_COMPILER_ID})")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
