fn main() {} // placeholder: the benchmark is being written
