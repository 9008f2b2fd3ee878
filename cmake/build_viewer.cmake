# Bundles the report viewer (web/) into OUT: `npm ci` first when web/node_modules is missing or
# older than web/package-lock.json (as scripts/web.sh does), then `node build.mjs --out OUT`.
#   cmake -DNODE=node -DNPM=npm -DWEB_DIR=SRC/web -DOUT=FILE -P build_viewer.cmake
foreach(v NODE NPM WEB_DIR OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "build_viewer.cmake: ${v} is not set")
  endif()
endforeach()

set(stamp "${WEB_DIR}/node_modules/.package-lock.json")
if(NOT EXISTS "${stamp}" OR "${WEB_DIR}/package-lock.json" IS_NEWER_THAN "${stamp}")
  message(STATUS "web: npm ci (web/node_modules is missing or older than package-lock.json)")
  execute_process(COMMAND "${NPM}" ci --no-audit --no-fund --loglevel=error
                  WORKING_DIRECTORY "${WEB_DIR}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "web: npm ci failed (${rc}); run `bash scripts/web.sh` and build again")
  endif()
endif()

execute_process(COMMAND "${NODE}" build.mjs --out "${OUT}" WORKING_DIRECTORY "${WEB_DIR}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "web: node build.mjs failed (${rc})")
endif()
