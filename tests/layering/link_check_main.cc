// The program of the link checks (tests/layering/CMakeLists.txt): each is this empty main linked
// with every object of one area library and nothing but the areas it states.
int main() { return 0; }
