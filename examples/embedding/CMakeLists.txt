# Only the headers-and-libraries a user of the installed package links (see docs/embedding.md).
rmdp_add_executable(rmdp_embedding_example
  SOURCES embedding_example.cpp
  DEPENDS rmdp::model rmdp::learn)

# The whole workflow from a domain file to S2L-RL with transfer (docs/embedding.md).
rmdp_add_executable(rmdp_transfer_example
  SOURCES transfer_example.cpp
  DEPENDS rmdp::domain rmdp::abstraction rmdp::agents rmdp::experiment rmdp::transfer)
