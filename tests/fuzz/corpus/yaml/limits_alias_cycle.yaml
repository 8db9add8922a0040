a: &self [1, *self]
b: &m {c: {d: *m}}
