heliotrope_test(cli_test cli_test.cc)
target_compile_definitions(cli_test PRIVATE HELIOTROPE_CLI="$<TARGET_FILE:heliotrope_cli>")
add_dependencies(cli_test heliotrope_cli)
