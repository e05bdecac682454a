# The reference pages made from the program (each command's --help, the scene key table) are the
# program's: this test fails when a committed page differs from what scripts/docs.sh makes now,
# and says which command regenerates it.
add_test(NAME Docs.GeneratedPagesAreCurrent
         COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/docs.sh --check $<TARGET_FILE:granwave>)
