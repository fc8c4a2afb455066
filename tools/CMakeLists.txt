# Tools that need build-tree paths get them from here.
configure_file(skuba-env.sh.in ${PROJECT_BINARY_DIR}/skuba-env.sh @ONLY)
