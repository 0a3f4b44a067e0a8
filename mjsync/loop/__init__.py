"""The batched simulation loop: its compiled interfaces (`abi`), MuJoCo from compiled code
(`ffi`), the kernel (`kernel`) and the hooks around the physics step (`hooks`)."""
