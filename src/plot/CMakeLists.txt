# The plotting library: OpenCV and the standard library only, nothing else of
# jcsweep's (report/ draws jcsweep's figures with it).
jcsweep_add_library(plot
  SOURCES colour.cc figure.cc figure_grid.cc heat_map.cc heat_map_layout.cc legend.cc
          opencv_serial.cc panel_layout.cc png.cc range.cc raster.cc text.cc ticks.cc
  DEPS ${OpenCV_LIBS})
