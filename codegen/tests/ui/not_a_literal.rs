// The input must be one string literal.
codegen::model!(pendulum);

fn main() {}
