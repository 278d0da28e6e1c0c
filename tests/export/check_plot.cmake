# cmake -DPYTHON=python3 -DSCRIPT=tools/plot_timeseries.py -DOUT=dir -P check_plot.cmake
# The plot script on two examples' CSV files (a world example's columns, and spin's own):
# each must exit 0 and write a PNG (its 8-byte signature, and more than a few kilobytes, as
# three labelled panels of curves are).
foreach(name bounce spin)
  file(REMOVE ${OUT}/${name}.png)
  execute_process(COMMAND ${PYTHON} ${SCRIPT} ${OUT}/${name}.csv -o ${OUT}/${name}.png
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "plot_timeseries.py ${name}.csv: exit code ${rc}\n${out}\n${err}")
  endif()
  if(NOT EXISTS ${OUT}/${name}.png)
    message(FATAL_ERROR "plot_timeseries.py wrote no ${OUT}/${name}.png")
  endif()
  file(SIZE ${OUT}/${name}.png size)
  file(READ ${OUT}/${name}.png signature LIMIT 8 HEX)
  if(NOT signature STREQUAL "89504e470d0a1a0a" OR size LESS 5000)
    message(FATAL_ERROR "${OUT}/${name}.png is not a PNG of a plot (signature ${signature}, ${size} bytes)")
  endif()
  message(STATUS "${name}.png: ${size} bytes")
endforeach()
