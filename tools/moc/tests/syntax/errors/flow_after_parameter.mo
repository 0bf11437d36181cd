connector C
  Real v;
  parameter flow Real i;
end C;
