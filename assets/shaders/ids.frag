#version 450 core
// Object-id pass: writes each fragment's object id into an R32UI target (0 is the background).
flat in uint v_id;
out uint o_id;
void main() { o_id = v_id; }
