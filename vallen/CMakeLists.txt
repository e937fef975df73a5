file(GLOB vallen_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
hvi_add_module(vallen SOURCES ${vallen_sources}
               DEPS hvi::core SQLite::SQLite3 PkgConfig::FLAC pugixml::pugixml fmt::fmt)
