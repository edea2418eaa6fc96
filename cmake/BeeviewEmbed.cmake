# Text files compiled into a library or executable (plot scripts, the demo track).
# beeview_embed_text(OUT_VAR NAMESPACE SYMBOL FILE) generates a source defining
# `const char* const NAMESPACE::SYMBOL` holding FILE's text, and appends its
# path to the list OUT_VAR. FILE's changes re-run the configuration.
set(BEEVIEW_EMBED_TEMPLATE ${CMAKE_CURRENT_LIST_DIR}/embedded_text.cpp.in)
function(beeview_embed_text out_var namespace symbol source)
  file(READ ${source} EMBED_TEXT)
  set(EMBED_SYMBOL ${symbol})
  set(EMBED_NAMESPACE ${namespace})
  file(RELATIVE_PATH EMBED_SOURCE ${PROJECT_SOURCE_DIR} ${source})
  configure_file(${BEEVIEW_EMBED_TEMPLATE} ${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${source})
  set(${out_var} ${${out_var}} ${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp PARENT_SCOPE)
endfunction()
