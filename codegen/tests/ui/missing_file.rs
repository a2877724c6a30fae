// A path that exists nowhere: one error naming it and where it was looked for; the stub
// module (named after the file) keeps the use below from cascading.
codegen::model!("no_such_file.model");

fn main() {
    let _ = no_such_file::NoSuchFile::default();
}
