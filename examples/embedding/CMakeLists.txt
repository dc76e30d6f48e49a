# Only the headers-and-libraries a user of the installed package links (see docs/embedding.md).
rmdp_add_executable(rmdp_embedding_example
  SOURCES embedding_example.cpp
  DEPENDS rmdp::model rmdp::learn)
