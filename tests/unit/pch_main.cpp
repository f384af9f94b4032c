// The translation unit that builds the unit tests' precompiled header
// (tests/CMakeLists.txt); it tests nothing itself.
int main() { return 0; }
