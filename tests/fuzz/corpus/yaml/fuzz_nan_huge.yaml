name: .nan
x: [1e308, -1e309, .inf, -.inf, 0x7fffffffffffffffff]
