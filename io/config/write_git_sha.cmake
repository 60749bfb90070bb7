# Writes OUTPUT (a C++ header) with the commit of the source tree SOURCE_DIR — its short
# SHA, "-dirty" when tracked files differ from it, "unknown" outside git — at every
# build, rewriting the file only when that changes (so nothing recompiles otherwise).
#   cmake -DSOURCE_DIR=<tree> -DOUTPUT=<header> -P write_git_sha.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE sha OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT sha)
  set(sha "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  if(changes)
    set(sha "${sha}-dirty")
  endif()
endif()
set(text "// Generated at build time by io/config/write_git_sha.cmake: the source tree's commit.
#pragma once

namespace geospar::build_info {
inline constexpr const char* git_sha = \"${sha}\";
}  // namespace geospar::build_info
")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
