# Compiles every .java file below SRC_DIR into OUT_DIR (a glob is needed at build time,
# since lcm-gen decides the file names).
file(GLOB_RECURSE sources "${SRC_DIR}/*.java")
execute_process(COMMAND "${JAVAC}" -nowarn -cp "${CLASSPATH}" -d "${OUT_DIR}" ${sources}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "javac failed on the generated LCM types")
endif()
