//! Marker motion capture onto a rig (survey §4.3.1): removing the head's rigid motion from the
//! markers (`stabilise`), and solving the rig's weights at the markers frame by frame on the shared
//! solver (`marker_solve`, Eq 4.2/4.3 through the direct-manipulation problem builder).

pub mod marker_solve;
pub mod stabilise;
