# Compiles schema/NNN_name.sql into a C++ source at configure time: the binary knows its own
# latest schema version, and the files in schema/ stay the single source of truth.
function(jamlab_embed_schema out_file schema_dir)
  file(GLOB sql_files CONFIGURE_DEPENDS "${schema_dir}/[0-9]*.sql")
  list(SORT sql_files)
  set(body "")
  set(last 0)
  foreach(f ${sql_files})
    get_filename_component(name ${f} NAME)
    string(REGEX MATCH "^[0-9]+" num ${name})
    math(EXPR version "${num}")
    if(NOT version GREATER last)
      message(FATAL_ERROR "schema/${name}: versions must increase without duplicates")
    endif()
    set(last ${version})
    file(READ ${f} sql)
    string(FIND "${sql}" ")jamlab_sql\"" clash)
    if(NOT clash EQUAL -1)
      message(FATAL_ERROR "schema/${name} contains the raw-string delimiter")
    endif()
    string(APPEND body "      {${version}, \"${name}\", R\"jamlab_sql(${sql})jamlab_sql\"},\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
  endforeach()
  set(content "// Generated from schema/*.sql by orchestrator/embed_schema.cmake; do not edit.
#include \"db/migrations.hpp\"

namespace jamlab::orch {

const std::vector<Migration>& embedded_migrations() {
  static const std::vector<Migration> m = {
${body}  };
  return m;
}

}  // namespace jamlab::orch
")
  file(CONFIGURE OUTPUT ${out_file} CONTENT "${content}" @ONLY)
endfunction()
