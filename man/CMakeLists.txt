# Man pages of the command line, made at build time with help2man (Debian package help2man,
# tools/bootstrap.sh) from the tool's own help text, so that they cannot drift from it:
# magadcs.1 from `magadcs --help` and magadcs-SUB.1 from `magadcs SUB --help` (git-style names),
# into ${PROJECT_BINARY_DIR}/man, installed into ${CMAKE_INSTALL_MANDIR}/man1 (component doc).
# tests/man/ checks each page against its --help.
include(GNUInstallDirs)
# The subcommands of apps/magadcs/main.cpp, in its order (tests/man/ makes a test per page).
set(MAGADCS_SUBCOMMANDS field simulate design floquet optimize tune robustness run reproduce coil analyze campaign
    CACHE INTERNAL "subcommands of magadcs with a man page")
find_program(MAGADCS_HELP2MAN help2man)
if(NOT MAGADCS_HELP2MAN)
  message(WARNING "help2man not found (Debian package help2man; tools/bootstrap.sh installs it): "
          "the man pages are not built")
  return()
endif()

set(man_dir ${PROJECT_BINARY_DIR}/man)
set(make_page ${CMAKE_CURRENT_SOURCE_DIR}/make_page.sh)
string(REPLACE ";" " " see_also "${MAGADCS_SUBCOMMANDS}")
set(pages "")
foreach(sub - ${MAGADCS_SUBCOMMANDS})
  if(sub STREQUAL "-")
    set(page ${man_dir}/magadcs.1)
  else()
    set(page ${man_dir}/magadcs-${sub}.1)
  endif()
  add_custom_command(OUTPUT ${page}
    COMMAND sh ${make_page} ${MAGADCS_HELP2MAN} $<TARGET_FILE:magadcs_cli> ${PROJECT_VERSION} ${sub} ${page}
            "${see_also}"
    DEPENDS magadcs_cli ${make_page}
    COMMENT "man page ${page}"
    VERBATIM)
  list(APPEND pages ${page})
endforeach()
add_custom_target(magadcs_man ALL DEPENDS ${pages})
install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT doc)
