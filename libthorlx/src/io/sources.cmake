# Channel data sets: ISO-MME and CSV files, unit conversion to SI.
list(APPEND THORLX_SOURCES src/io/iso_mme.cpp src/io/channel_csv.cpp src/io/units.cpp src/io/text.cpp src/io/output_folder.cpp src/io/json_text.cpp src/io/gzip_base64.cpp)
