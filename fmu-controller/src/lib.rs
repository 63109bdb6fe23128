//! QuadrotorController (model code lands with its own issue).
