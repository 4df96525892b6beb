# Channel data-set I/O: ISO-MME, CSV, units.
thorlx_add_test(test_io_units io/units_test.cpp)
thorlx_add_test(test_io_iso_mme io/iso_mme_test.cpp)
thorlx_add_test(test_io_channel_csv io/channel_csv_test.cpp)
thorlx_add_test(test_io_output_folder io/output_folder_test.cpp)
