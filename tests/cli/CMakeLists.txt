add_test(NAME cli_version COMMAND magadcs_cli --version)
