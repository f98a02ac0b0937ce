//! Pictures of XBSC scenes.
