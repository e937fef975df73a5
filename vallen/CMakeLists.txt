hvi_module_files(${CMAKE_CURRENT_SOURCE_DIR} vallen_sources vallen_headers)
hvi_add_module(vallen SOURCES ${vallen_sources} HEADERS ${vallen_headers}
               DEPS hvi::core SQLite::SQLite3 PkgConfig::FLAC pugixml::pugixml fmt::fmt)
