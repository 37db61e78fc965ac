# sil/: the SIL processes (dct-plant, dct-tcu, dct-sil) and the launch report.
add_subdirectory(bridge)
