//! `tidegraph dot [GRAPH] [--graph FILE] [--scene FILE]`

pub fn run(input: &crate::GraphArgs) -> u8 {
    match input.open() {
        Ok((_, c)) => {
            print!("{}", tidegraph::dot::to_dot(&c));
            0
        }
        Err(code) => code,
    }
}
