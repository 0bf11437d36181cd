model M
  model A
    replaceable model B
      Real x = 1;
    end B;
  end A;
  model C
    extends A;
  end C;
  replaceable model R = C;
  model D
    extends R;
  end D;
  D d;
end M;
