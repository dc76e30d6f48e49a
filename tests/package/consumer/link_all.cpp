// Linked against every exported rmdp:: target (see CMakeLists.txt); uses none of them.
int main() {
  return 0;
}
