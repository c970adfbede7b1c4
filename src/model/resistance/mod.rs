//! Resistance methods of a loading condition (MODEL.md §1.4): the documented regression method
//! (§1.4.1), Holtrop–Mennen (§1.4.4) and a user's speed–resistance table (§1.4.5). Each gives the
//! calm-water resistance that the P19 regression is fitted to, and the flat-plate friction R_F on
//! which the air layer acts (P9) the same way for every method.

pub mod holtrop_mennen;
