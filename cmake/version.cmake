# Writes DST (version.h) from the git state of SRC, at every build, touching
# the file only when it changes: provenance names the commit actually built.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown")
elseif(dirty)
  set(commit "${commit}-dirty")
endif()
set(text "#pragma once\n#define JAMSCALE_VERSION \"${VERSION}\"\n#define JAMSCALE_GIT_COMMIT \"${commit}\"\n")
if(EXISTS ${DST})
  file(READ ${DST} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${DST} "${text}")
endif()
