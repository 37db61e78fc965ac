# tests/secoc: SecOC-style authentication (firmware/secoc). unit = freshness reconstruction,
# known-answer MACs, forged / replayed / reordered / lost PDUs, the key file.
dct_add_gtest(secoc_test unit
  SOURCES freshness_test.cpp secured_pdu_test.cpp attack_test.cpp key_file_test.cpp
          key_store_test.cpp
  LIBS dct_secoc)
