mod figures;
mod report;
mod trace;

fn main(){}
