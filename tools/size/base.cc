// Size-check baseline: the board runtime and an empty main. tools/size_report subtracts
// this image from with_engine.elf to get what the engine itself costs.
int main() { return 0; }
