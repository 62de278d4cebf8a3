# Fails when an ATE figure of a rivermap-eval JSON report exceeds its bound.
# Usage: cmake -DREPORT=report.json -DCHECKS="section:kind:bound;..." -P check_ate.cmake
#   kind is horizontal or vertical (ATE RMSE in metres).
file(READ "${REPORT}" json)
set(failed "")
foreach(check IN LISTS CHECKS)
  string(REPLACE ":" ";" parts "${check}")
  list(GET parts 0 section)
  list(GET parts 1 kind)
  list(GET parts 2 bound)
  string(JSON value ERROR_VARIABLE missing GET "${json}" sections ${section} ate ${kind} rmse_m)
  if(missing OR NOT value MATCHES "^[0-9.eE+-]+$")
    # A section the trajectory never entered must not pass as "within bounds".
    string(APPEND failed "  ${section} ${kind}: no ATE figure in the report (${value}${missing})\n")
  elseif(value GREATER bound)
    string(APPEND failed "  ${section} ${kind} ATE RMSE ${value} m > ${bound} m\n")
  else()
    message(STATUS "${section} ${kind} ATE RMSE ${value} m <= ${bound} m")
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "${REPORT}:\n${failed}")
endif()
