//! Readers of recorded data. So far: MATLAB 5 MAT files (the IPIX coherent radar records).

pub mod mat;
