# fmt, spdlog and toml++ compiled into coldgas from their Debian headers (libfmt-dev,
# libspdlog-dev, libtomlplusplus-dev), one translation unit each, in place of Debian's shared
# libfmt.so, libspdlog.so and libtomlplusplus.so (issue 24): with no C++ shared library left, the
# executable links the C++ runtime statically (tools/CMakeLists.txt), and a process does not
# relocate libstdc++'s ~1700 symbols and spdlog's ~1200 at every start. The headers are the
# packages' own, in /usr/include; nothing is copied. The same versions as the shared libraries, so the same parser,
# formatter and logger.
add_library(coldgas_fmt STATIC fmt_library.cpp)
add_library(coldgas::fmt ALIAS coldgas_fmt)

add_library(coldgas_spdlog STATIC spdlog_library.cpp)
add_library(coldgas::spdlog ALIAS coldgas_spdlog)
target_compile_definitions(coldgas_spdlog PUBLIC SPDLOG_COMPILED_LIB SPDLOG_FMT_EXTERNAL)
target_link_libraries(coldgas_spdlog PUBLIC coldgas::fmt Threads::Threads)
if(COLDGAS_SANITIZE OR COLDGAS_FUZZ)
  # fmt's and spdlog's compiled parts are outside the sanitizers and the fuzzer's coverage, as
  # Debian's libfmt.so and libspdlog.so were when the sanitizer tree linked them (before issue 24):
  # libraries of their own, well fuzzed upstream, that read no input of coldgas's; they format and
  # log what coldgas hands them, and coldgas's calls, the templates it instantiates, are compiled
  # in its own files, instrumented. toml++ (below) parses the text the fuzzers feed: instrumented.
  # Measured (clang, -O1 -g1, CPU at load ~5): spdlog_library.cpp 13.4 s instrumented, 7.6 s not;
  # fmt_library.cpp 5.4 s, 2.8 s.
  target_compile_options(coldgas_fmt PRIVATE -fno-sanitize=all)
  target_compile_options(coldgas_spdlog PRIVATE -fno-sanitize=all)
endif()

add_library(coldgas_toml STATIC toml_library.cpp)
add_library(coldgas::toml ALIAS coldgas_toml)
target_compile_definitions(coldgas_toml PUBLIC TOML_HEADER_ONLY=0)
target_compile_features(coldgas_toml PUBLIC cxx_std_17)
if(COLDGAS_SANITIZE AND NOT COLDGAS_FUZZ)  # with it: fuzz/instrument.cmake's ignore list instead
  # toml++ 3.3.0's own undefined behaviour (an unreachable point reached for a value followed by
  # U+00A1-U+0499, tests/scenario/toml_input_test.cpp; fuzz/instrument.cmake ignores it the same
  # way): its parser stays outside UBSan, as Debian's shared library was. AddressSanitizer stays on.
  target_compile_options(coldgas_toml PRIVATE -fno-sanitize=undefined)
endif()
