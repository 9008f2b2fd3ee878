# nothing but comments
# here
