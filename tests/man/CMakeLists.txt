# One ctest test per man page (man/CMakeLists.txt): the page against the --help it was made from.
# Where help2man is absent the pages are not built and the tests are skipped (exit 77), not passed.
foreach(sub - ${MAGADCS_SUBCOMMANDS})
  if(sub STREQUAL "-")
    set(name man.magadcs)
  else()
    set(name man.magadcs-${sub})
  endif()
  add_test(NAME ${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/man_test.py $<TARGET_FILE:magadcs_cli>
                   ${PROJECT_BINARY_DIR}/man ${sub})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
