// The model file's error is one compile error at the macro's literal, naming
// `file:line:col`; the stub module keeps the use below from cascading.
codegen::model!("bad_value.model");

fn main() {
    let _ = pendulum::Pendulum::default();
}
