# Style gates that run with the suite.
add_test(NAME lint.clang_format COMMAND ${PROJECT_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(lint.clang_format PROPERTIES LABELS lint TIMEOUT 120)
# The core must not include DDS headers (also enforced at configure time).
add_test(NAME lint.core_is_transport_free
  COMMAND sh -c "! grep -rEn '#[[:space:]]*include[[:space:]]*[<\"](fastdds|fastrtps|fastcdr)/' '${PROJECT_SOURCE_DIR}/core'")
set_tests_properties(lint.core_is_transport_free PROPERTIES LABELS lint)
# Every public core header documents itself (file comment; a comment before each namespace-scope type and free
# function): tools/check_core_docs.sh. The self-test proves the checker still finds what it is meant to find.
add_test(NAME lint.core_docs COMMAND sh ${PROJECT_SOURCE_DIR}/tools/check_core_docs.sh)
add_test(NAME lint.core_docs_self_test COMMAND sh ${PROJECT_SOURCE_DIR}/tools/check_core_docs.sh --self-test)
set_tests_properties(lint.core_docs lint.core_docs_self_test PROPERTIES LABELS lint TIMEOUT 60)
