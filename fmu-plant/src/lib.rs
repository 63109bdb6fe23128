//! QuadrotorPlant (stub until the model lands).
