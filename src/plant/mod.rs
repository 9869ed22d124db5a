//! The simulated dual arm: two arms, the held object, contacts, integrator.
