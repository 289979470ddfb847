# Writes OUT, a C++ source defining `extern const char* const NAME = R"(...)"` for each text file in
# FILES ("|"-separated name=path entries), so shaders live as files but ship inside the binary.
set(body "// Generated from assets/shaders by cmake/embed_text.cmake. Do not edit.\nnamespace cw::embedded {\n")
string(REPLACE "|" ";" entries "${FILES}")
foreach(entry ${entries})
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 name)
  list(GET pair 1 path)
  file(READ ${path} text)
  string(APPEND body "extern const char* const ${name};\nconst char* const ${name} = R\"cw_embed(${text})cw_embed\";\n")
endforeach()
string(APPEND body "}  // namespace cw::embedded\n")
file(WRITE ${OUT}.tmp "${body}")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
