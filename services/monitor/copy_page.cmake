# cmake -DPAGE=deploy/monitor -DOUT=<build>/share/gyrocosim/monitor -P copy_page.cmake
# The page's files and uPlot's (from node_modules, installed by npm ci) into OUT; a file
# that is not there is left out (gyro-monitor then names it when it starts).
file(MAKE_DIRECTORY ${OUT})
foreach(f ${PAGE}/index.html ${PAGE}/monitor.js ${PAGE}/monitor.css
          ${PAGE}/node_modules/uplot/dist/uPlot.iife.min.js ${PAGE}/node_modules/uplot/dist/uPlot.min.css)
  get_filename_component(name ${f} NAME)
  if(EXISTS ${f})
    file(COPY_FILE ${f} ${OUT}/${name} ONLY_IF_DIFFERENT)
  else()
    file(REMOVE ${OUT}/${name})
  endif()
endforeach()
