# Compiler options shared by every target.
# Bit-identical results are promised for the same binary on the same instruction set, so no
# floating-point contraction (FMA changes rounding) and never -ffast-math. No errno from sqrt and no
# trapping floating point change no value; they let the batched contact law (core/ContactBatch.h)
# vectorise (sqrt becomes one instruction; the caps' selects may evaluate both sides).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_library(sgf_options INTERFACE)
target_compile_options(sgf_options INTERFACE -Wall -Wextra -ffp-contract=off -fno-fast-math -fno-math-errno -fno-trapping-math)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

option(SGF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SGF_SANITIZE)
  target_compile_options(sgf_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(sgf_options INTERFACE -fsanitize=address,undefined)
endif()
