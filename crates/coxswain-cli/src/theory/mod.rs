//! The theory's figure of `V(t)` ([`figure`]) and its report section ([`section`]), drawn from
//! the measurements of [`coxswain_studies::theory`].

pub mod figure;
pub mod section;
