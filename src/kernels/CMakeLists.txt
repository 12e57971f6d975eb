# sources of src/kernels are added here
