rigid_add_example(NAME spin LIBRARIES rigid::core)
