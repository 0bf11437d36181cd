model A
  Real x = 1;
end A;
block B
  extends A;
end B;
