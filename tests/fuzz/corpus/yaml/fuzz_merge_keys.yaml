base: &b {x: 1}
name: {<<: *b, <<: *b}
