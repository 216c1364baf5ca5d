# Style gates that run with the suite.
add_test(NAME lint.clang_format COMMAND ${PROJECT_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(lint.clang_format PROPERTIES LABELS lint TIMEOUT 120)
# The core must not include DDS headers (also enforced at configure time).
add_test(NAME lint.core_is_transport_free
  COMMAND sh -c "! grep -rEn '#[[:space:]]*include[[:space:]]*[<\"](fastdds|fastrtps|fastcdr)/' '${PROJECT_SOURCE_DIR}/core'")
set_tests_properties(lint.core_is_transport_free PROPERTIES LABELS lint)
