fn main() {
    std::process::exit(pfc::cli::run());
}
