# sources of src/fft are added here
