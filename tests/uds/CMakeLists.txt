# tests/uds: the UDS server (firmware/uds) over bytes, label firmware: services, NRCs,
# sessions and S3, SecurityAccess, the fault memory.
dct_add_gtest(uds_server_test firmware SOURCES uds_server_test.cpp LIBS dct_uds dct_catalogue)
