# The configure step refuses an IGRF-14 table that is not IAGA's byte for byte (ctest
# field.embed_rejects_edited_table, tests/CMakeLists.txt): a copy of data/igrf14coeffs.txt with
# one coefficient changed must stop magadcs_embed_builtin with the message naming the file and
# both hashes.   cmake -DSOURCE_DIR=... -DWORK_DIR=... -P embed_sha_test.cmake
include(${SOURCE_DIR}/cmake/embed_builtin.cmake)
file(READ ${SOURCE_DIR}/data/igrf14coeffs.txt table)
string(REPLACE "g  1  0 -31543" "g  1  0 -31544" edited "${table}")
if(edited STREQUAL table)
  message(FATAL_ERROR "embed_sha_test: the row g 1 0 was not found to edit")
endif()
file(MAKE_DIRECTORY ${WORK_DIR})
file(WRITE ${WORK_DIR}/igrf14coeffs.txt "${edited}")
magadcs_embed_builtin(${WORK_DIR}/builtin_data.cpp ${SOURCE_DIR}/data/thesis_table_b1.txt
                      ${WORK_DIR}/igrf14coeffs.txt ${WORK_DIR}/no-wmm.json)
message(FATAL_ERROR "embed_sha_test: the edited table was accepted")
