# Compiler options shared by every target.
# Bit-identical results are promised for the same binary, so the compiler never contracts a·b + c into
# an FMA on its own (-ffp-contract=off: it would do so on an instruction set that has FMA and not on one
# that lacks it) and never reassociates (-ffast-math). The engine's hot loops fuse where their source
# says std::fma, which rounds once everywhere: an instruction in their AVX-512 and AVX2 + FMA clones,
# libm's exact fma on the x86-64 baseline, so all three clones give the same bits (core/ContactBatch.h). The
# elementary functions (sin, exp, log, ...) come from core/PortableMath.h, not from libm, whose variants glibc
# picks by the CPU. No errno from sqrt and no trapping floating point change no value; they let the batched
# contact law vectorise (sqrt becomes one instruction; the caps' selects may evaluate both sides).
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
